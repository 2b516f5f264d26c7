; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-drop-third-term.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 02-drop-third-term: line 4 (termwise): <M^t - P_hat^t, R_hat> <= 0 (M^t <= P_hat^t entrywise, R_hat >= 0) is dropped
; lemmas: inner_sign, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L2 L2b)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const i1 Real) ; <P^t - M^t, R>
(declare-const i2 Real) ; <M^t, R - R_hat>
(declare-const i3 Real) ; <M^t - P_hat^t, R_hat>
(assert (<= i3 0.0)) ; [lemma: inner_sign] M^t <= P_hat^t entrywise, R_hat >= 0
(define-fun goal () Bool (<= (+ (+ i1 i2) i3) (+ i1 i2)))
(assert (not goal))
(check-sat)
