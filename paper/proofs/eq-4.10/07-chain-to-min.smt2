; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-chain-to-min.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 07-chain-to-min: lines 1-7 (corrected): ||M^{t+1}_{s0}||_1 >= ||M^t_{s0}||_1 min_s ||P_bar_s||_1; these lines use only non-negative entries (they hold for sub-stochastic rows too)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const N1 Real) ; ||M^{t+1}_{s0}||_1 (line 1 of the chain)
(declare-const N2 Real) ; sum_{s'} min(sum_s P^t_{s0,s} P_{s,s'}, sum_s P_hat^t_{s0,s} P_hat_{s,s'}) (line 2)
(declare-const N3 Real) ; sum_{s'} sum_s min(P^t_{s0,s} P_{s,s'}, P_hat^t_{s0,s} P_hat_{s,s'}) (line 3)
(declare-const N4 Real) ; sum_{s'} sum_s min(M^t_{s0,s} P_{s,s'}, M^t_{s0,s} P_hat_{s,s'}) (line 4)
(declare-const N5 Real) ; sum_s sum_{s'} M^t_{s0,s} min(P_{s,s'}, P_hat_{s,s'}) (line 5)
(declare-const N6 Real) ; sum_s M^t_{s0,s} ||P_bar_s||_1 (line 6)
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const m_next Real) ; ||M^{t+1}_{s0}||_1
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (= m_next N1)) ; [definition: line 1]
(assert (= N1 N2)) ; [step: 01-power]
(assert (>= N2 N3)) ; [step: 02-min-inside]
(assert (>= N3 N4)) ; [step: 03-min-of-factors]
(assert (= N4 N5)) ; [step: 04-factor]
(assert (= N5 N6)) ; [step: 05-sum-over-next-state]
(assert (>= N6 (* m o_min))) ; [step: 07-corrected-min]
(define-fun goal () Bool (>= m_next (* m o_min)))
(assert (not goal))
(check-sat)
