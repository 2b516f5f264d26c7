; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 bernoulli-base.smt2
; proof: order-bounds (claims: order-bounds)
; step bernoulli-base: Bernoulli's inequality at t = 0: 1 - q^0 = 0 <= 0
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const t Real) ; step
(assert (= q_t 1.0)) ; [definition: q^0 = 1]
(assert (= t 0.0)) ; [definition: t = 0]
(define-fun goal () Bool (<= (- 1.0 q_t) (* t (- 1.0 q))))
(assert (not goal))
(check-sat)
