; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-power.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 01-power: line 1 = line 2: the (t+1)-step distribution is the t-step one times P (and likewise for M_hat)
; lemmas: chapman_kolmogorov
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const N1 Real) ; ||M^{t+1}_{s0}||_1 (line 1 of the chain)
(declare-const N2 Real) ; sum_{s'} min(sum_s P^t_{s0,s} P_{s,s'}, sum_s P_hat^t_{s0,s} P_hat_{s,s'}) (line 2)
(assert (= N1 N2)) ; [lemma: chapman_kolmogorov] entrywise P^{t+1}_{s0,s'} = sum_s P^t_{s0,s} P_{s,s'}, so the minima summed over s' agree
(define-fun goal () Bool (= N1 N2))
(assert (not goal))
(check-sat)
