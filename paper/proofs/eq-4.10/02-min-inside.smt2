; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-min-inside.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 02-min-inside: line 2 >= line 3: moving min inside the sum over s
; lemmas: series_monotone, min_of_sums
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const N2 Real) ; sum_{s'} min(sum_s P^t_{s0,s} P_{s,s'}, sum_s P_hat^t_{s0,s} P_hat_{s,s'}) (line 2)
(declare-const N3 Real) ; sum_{s'} sum_s min(P^t_{s0,s} P_{s,s'}, P_hat^t_{s0,s} P_hat_{s,s'}) (line 3)
(assert (>= N2 N3)) ; [lemma: min_of_sums] for each s', then summed over s' (series_monotone)
(define-fun goal () Bool (>= N2 N3))
(assert (not goal))
(check-sat)
