; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 l1_drift-t.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step l1_drift-t: l1_drift is non-decreasing in t
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const t Real) ; step
(declare-const t_2 Real) ; a second t
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= t 0.0)) ; [domain] t >= 0
(assert (>= t_2 0.0)) ; [domain] t >= 0 (for t_2)
(assert (<= t t_2)) ; [domain] t <= t_2
(define-fun goal () Bool (<= (* t eps_T) (* t_2 eps_T)))
(assert (not goal))
(check-sat)
