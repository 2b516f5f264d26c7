; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-sharp-vmax-one-state.smt2
; proof: order-bounds (claims: order-bounds)
; step 05-sharp-vmax-one-state: with one state, min(eps_R/(1-gamma), v_max) <= min(Eq. 4.13, v_max)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const v_max Real) ; value bound
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R v_max) (> v_max 0.0))) ; [domain] 0 <= eps_R <= the reward range
(define-fun goal () Bool (let ((a!1 (ite (<= (/ eps_R (- 1.0 gamma)) v_max)
                (/ eps_R (- 1.0 gamma))
                v_max))
      (a!2 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!3 (/ (+ eps_R (* gamma (/ eps_T 2.0) v_max)) a!2)))
  (<= a!1 (ite (<= a!3 v_max) a!3 v_max)))))
(assert (not goal))
(check-sat)
