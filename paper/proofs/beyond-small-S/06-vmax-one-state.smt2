; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-vmax-one-state.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 06-vmax-one-state: under Theorem 2's premises with one state (values in [0, v_max]) the gap is at most min(eps_R/(1-gamma), v_max), attained by R = (1-gamma) v_max and R_hat = max(0, R - eps_R)
; lemmas: bellman_unique, value_range, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V(s)
(declare-const V_MAX Real) ; v_max
(declare-const W Real) ; V_hat(s)
(declare-const eps_R Real) ; reward error
(declare-const gamma Real) ; discount
(declare-const r Real) ; R(s)
(declare-const rh Real) ; R_hat(s)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (> V_MAX 0.0) (>= eps_R 0.0) (<= eps_R V_MAX))) ; [domain] 0 <= eps_R <= v_max
(assert (and (= V (+ r (* gamma V))) (= W (+ rh (* gamma W))))) ; [lemma: bellman] one state: both models return all mass to it
(assert (let ((a!1 (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)))
  (and a!1 (>= r 0.0) (>= rh 0.0)))) ; [premise: Eq. 4.3, R >= 0]
(assert (and (<= V V_MAX) (<= W V_MAX))) ; [premise: Theorem 2] values at most v_max
(define-fun goal () Bool (let ((a!1 (ite (<= (/ eps_R (- 1.0 gamma)) V_MAX)
                (/ eps_R (- 1.0 gamma))
                V_MAX))
      (a!3 (ite (<= eps_R (* (- 1.0 gamma) V_MAX))
                (/ eps_R (- 1.0 gamma))
                V_MAX)))
(let ((a!2 (<= (ite (>= (- V W) 0.0) (- V W) (- (- V W))) a!1)))
  (and a!2 (= a!1 a!3)))))
(assert (not goal))
(check-sat)
