; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 bernoulli-step.smt2
; proof: order-bounds (claims: order-bounds)
; step bernoulli-step: Bernoulli's inequality, induction step: 1 - q^(t+1) = (1 - q^t) + q^t (1 - q) <= (t + 1)(1 - q)
; lemmas: power_range, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (<= (- 1.0 q_t) (* t (- 1.0 q)))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_next Real) ; (1 - eps_T/2)^(t+1)
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const t Real) ; step
(assert (and (>= q 0.0) (<= q 1.0))) ; [domain] 0 <= q <= 1
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(assert (= q_next (* q q_t))) ; [lemma: power_range] q^(t+1)
(assert (<= (- 1.0 q_t) (* t (- 1.0 q)))) ; [premise: induction hypothesis]
(define-fun goal () Bool (<= (- 1.0 q_next) (* (+ t 1.0) (- 1.0 q))))
(assert (not goal))
(check-sat)
