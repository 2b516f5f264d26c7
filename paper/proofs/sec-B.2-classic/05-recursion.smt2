; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-recursion.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 05-recursion: lines 1-5: |V_{h,s} - V_hat_{h,s}| <= eps_R + eps_T (H-h-1)/2 + ||V_{h+1} - V_hat_{h+1}||_inf
; lemmas: sup_norm
; termwise: the goal holds for the generic term; lemma sup_norm gives the sums: (let ((a!1 (/ (* eps_T (- (- H h) 1.0)) 2.0))) (<= D0 (+ eps_R a!1 D1)))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D1 Real) ; ||V_{h+1} - V_hat_{h+1}||_inf
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const V Real) ; V_{h,s}
(declare-const Vh Real) ; V_hat_{h,s}
(declare-const a Real) ; <P^{pi_h}_s, V_{h+1}>
(declare-const ac Real) ; <P_s, V_{h+1} - k 1>
(declare-const b Real) ; <P_hat^{pi_h}_s, V_{h+1}>
(declare-const bc Real) ; <P_hat_s, V_{h+1} - k 1>
(declare-const c Real) ; <P_hat^{pi_h}_s, V_hat_{h+1}>
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const h Real) ; the step, 0 <= h <= H - 1
(declare-const lhs Real) ; |V_{h,s} - V_hat_{h,s}|
(assert (= lhs (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh))))) ; [definition: the gap at (h, s)]
(assert (let ((a!1 (+ eps_R
              (ite (>= (- a b) 0.0) (- a b) (- (- a b)))
              (ite (>= (- b c) 0.0) (- b c) (- (- b c))))))
  (<= (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh))) a!1))) ; [step: 01-bellman-triangle]
(assert (= (ite (>= (- a b) 0.0) (- a b) (- (- a b)))
   (ite (>= (- ac bc) 0.0) (- ac bc) (- (- ac bc))))) ; [step: 02-centring]
(assert (let ((a!1 (+ eps_R
              (ite (>= (- ac bc) 0.0) (- ac bc) (- (- ac bc)))
              (ite (>= (- b c) 0.0) (- b c) (- (- b c)))))
      (a!2 (/ (* eps_T (- (- H h) 1.0)) 2.0)))
  (<= a!1 (+ eps_R a!2 D1)))) ; [step: 04-holder]
(define-fun goal () Bool (let ((a!1 (/ (* eps_T (- (- H h) 1.0)) 2.0)))
  (<= lhs (+ eps_R a!1 D1))))
(assert (not goal))
(check-sat)
