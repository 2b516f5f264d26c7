; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 10-base.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 10-base: base case: M^0 = I, so ||M^0_{s0}||_1 = 1 = (1 - eps_T/2)^0
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const q_t Real) ; (1 - eps_T/2)^t
(assert (= m 1.0)) ; [definition: M^0_{s0} = e_{s0}]
(assert (= q_t 1.0)) ; [definition: x^0 = 1]
(define-fun goal () Bool (>= m q_t))
(assert (not goal))
(check-sat)
