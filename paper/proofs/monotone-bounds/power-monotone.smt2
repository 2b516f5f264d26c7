; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 power-monotone.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step power-monotone: 0 <= q_2 <= q <= 1 gives q_2^t <= q^t (induction on t: q_2^(t+1) = q_2 q_2^t <= q q^t)
; lemmas: power_range, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (<= q_t_2 q_t)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_2 Real) ; 1 - eps_T_2/2
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const q_t_2 Real) ; (1 - eps_T_2/2)^t
(assert (and (>= q_2 0.0) (<= q_2 q) (<= q 1.0))) ; [domain] 0 <= q_2 <= q <= 1
(assert (and (<= q_t_2 q_t) (>= q_t_2 0.0))) ; [premise: induction hypothesis]
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(define-fun goal () Bool (<= (* q_2 q_t_2) (* q q_t)))
(assert (not goal))
(check-sat)
