; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 l1_drift-eps_T.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step l1_drift-eps_T: l1_drift is non-decreasing in eps_T
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const eps_T_2 Real) ; a second eps_T
(declare-const t Real) ; step
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= t 0.0)) ; [domain] t >= 0
(assert (and (>= eps_T_2 0.0) (<= eps_T_2 2.0))) ; [domain] 0 <= eps_T <= 2 (for eps_T_2)
(assert (<= eps_T eps_T_2)) ; [domain] eps_T <= eps_T_2
(define-fun goal () Bool (<= (* t eps_T) (* t eps_T_2)))
(assert (not goal))
(check-sat)
