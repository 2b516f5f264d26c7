; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 classic_vmax-v_max.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step classic_vmax-v_max: classic_vmax is non-decreasing in v_max
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const v_max Real) ; value bound
(declare-const v_max_2 Real) ; a second v_max
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R v_max) (> v_max 0.0))) ; [domain] 0 <= eps_R <= the reward range
(assert (and (>= eps_R 0.0) (<= eps_R v_max_2) (> v_max_2 0.0))) ; [domain] 0 <= eps_R <= the reward range (for v_max_2)
(assert (<= v_max v_max_2)) ; [domain] v_max <= v_max_2
(define-fun goal () Bool (let ((a!1 (+ eps_R (/ (* (* gamma eps_T) v_max) 2.0)))
      (a!2 (+ eps_R (/ (* (* gamma eps_T) v_max_2) 2.0))))
  (<= (/ a!1 (- 1.0 gamma)) (/ a!2 (- 1.0 gamma)))))
(assert (not goal))
(check-sat)
