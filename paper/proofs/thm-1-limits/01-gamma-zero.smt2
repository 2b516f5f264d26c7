; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-gamma-zero.smt2
; proof: thm-1-limits (claims: thm-1-limits)
; step 01-gamma-zero: at gamma = 0, Eq. 4.11 equals eps_R
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(define-fun goal () Bool (let ((a!1 (- 1.0 (* 0.0 (- 1.0 (/ eps_T 2.0))))))
  (= (- 1.0 (/ (- 1.0 eps_R) a!1)) eps_R)))
(assert (not goal))
(check-sat)
