; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 sharp_vmax-gamma.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step sharp_vmax-gamma: sharp_vmax is non-decreasing in gamma
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const gamma_2 Real) ; a second gamma
(declare-const v_max Real) ; value bound
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R v_max) (> v_max 0.0))) ; [domain] 0 <= eps_R <= the reward range
(assert (and (>= gamma_2 0.0) (< gamma_2 1.0))) ; [domain] 0 <= gamma < 1 (for gamma_2)
(assert (<= gamma gamma_2)) ; [domain] gamma <= gamma_2
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0)))))
      (a!3 (- 1.0 (* gamma_2 (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) v_max)) a!1))
      (a!4 (/ (+ eps_R (* gamma_2 (/ eps_T 2.0) v_max)) a!3)))
  (<= (ite (<= a!2 v_max) a!2 v_max) (ite (<= a!4 v_max) a!4 v_max)))))
(assert (not goal))
(check-sat)
