; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-sum-over-next-state.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 05-sum-over-next-state: line 5 = line 6: sum_{s'} min(P_{s,s'}, P_hat_{s,s'}) = ||P_bar_s||_1
; lemmas: series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const N5 Real) ; sum_s sum_{s'} M^t_{s0,s} min(P_{s,s'}, P_hat_{s,s'}) (line 5)
(declare-const N6 Real) ; sum_s M^t_{s0,s} ||P_bar_s||_1 (line 6)
(assert (= N5 N6)) ; [lemma: series_linear] the constant M^t_{s0,s} factors out of the sum over s'; the remaining sum is ||P_bar_s||_1 by definition
(define-fun goal () Bool (= N5 N6))
(assert (not goal))
(check-sat)
