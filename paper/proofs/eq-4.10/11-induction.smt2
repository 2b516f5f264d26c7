; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 11-induction.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 11-induction: Eq. 4.10, induction step: ||M^t||_1 >= q^t and the chain give ||M^{t+1}||_1 >= q^(t+1), q = 1 - eps_T/2 >= 0
; lemmas: power_range, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (>= m q_t)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const m Real) ; ||M^t_{s0}||_1, the overlap mass of the t-step distributions
(declare-const m_next Real) ; ||M^{t+1}_{s0}||_1
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_next Real) ; (1 - eps_T/2)^(t+1)
(declare-const q_t Real) ; (1 - eps_T/2)^t
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (= q_next (* q q_t))) ; [lemma: power_range] q^(t+1) = q q^t
(assert (>= m q_t)) ; [premise: induction hypothesis] ||M^t_{s0}||_1 >= q^t
(assert (>= m_next (* m (- 1.0 (/ eps_T 2.0))))) ; [step: 09-chain]
(define-fun goal () Bool (>= m_next q_next))
(assert (not goal))
(check-sat)
