; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-bellman-triangle.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 01-bellman-triangle: lines 1-2: the undiscounted Bellman expansion, the triangle inequality and |R - R_hat| <= eps_R
; lemmas: bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V_{h,s}
(declare-const Vh Real) ; V_hat_{h,s}
(declare-const a Real) ; <P^{pi_h}_s, V_{h+1}>
(declare-const b Real) ; <P_hat^{pi_h}_s, V_{h+1}>
(declare-const c Real) ; <P_hat^{pi_h}_s, V_hat_{h+1}>
(declare-const eps_R Real) ; sup reward error at every step
(declare-const r Real) ; R^{pi_h}_s
(declare-const rh Real) ; R_hat^{pi_h}_s
(assert (= V (+ r (* 1.0 a)))) ; [lemma: bellman] V_h = R^{pi_h} + P^{pi_h} V_{h+1}
(assert (= Vh (+ rh (* 1.0 c)))) ; [lemma: bellman]
(assert (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)) ; [premise: Eq. 4.3 at step h]
(define-fun goal () Bool (let ((a!1 (+ eps_R
              (ite (>= (- a b) 0.0) (- a b) (- (- a b)))
              (ite (>= (- b c) 0.0) (- b c) (- (- b c))))))
  (<= (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh))) a!1)))
(assert (not goal))
(check-sat)
