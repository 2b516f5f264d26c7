; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 sharp_vmax_one_state-gamma.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step sharp_vmax_one_state-gamma: sharp_vmax_one_state is non-decreasing in gamma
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
(define-fun goal () Bool (let ((a!1 (ite (<= (/ eps_R (- 1.0 gamma)) v_max)
                (/ eps_R (- 1.0 gamma))
                v_max))
      (a!2 (ite (<= (/ eps_R (- 1.0 gamma_2)) v_max)
                (/ eps_R (- 1.0 gamma_2))
                v_max)))
  (<= a!1 a!2)))
(assert (not goal))
(check-sat)
