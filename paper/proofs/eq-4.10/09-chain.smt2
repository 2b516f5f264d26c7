; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 09-chain.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 09-chain: the chain: ||M^{t+1}_{s0}||_1 >= ||M^t_{s0}||_1 (1 - eps_T/2)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const m_next Real) ; ||M^{t+1}_{s0}||_1
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (>= m_next (* m o_min))) ; [step: 07-chain-to-min]
(assert (>= (* m o_min) (* m (- 1.0 (/ eps_T 2.0))))) ; [step: 08-eq-4.9]
(define-fun goal () Bool (>= m_next (* m (- 1.0 (/ eps_T 2.0)))))
(assert (not goal))
(check-sat)
