; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 l1_drift_sharp-eps_T-t.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step l1_drift_sharp-eps_T-t: 2(1 - q^t) is non-decreasing in eps_T (q^t falls) and in t (q^(t+1) <= q^t); overlap_drift q^t is non-increasing in both
; lemmas: power_range
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const eps_T_2 Real)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_2 Real) ; 1 - eps_T_2/2
(declare-const q_next Real) ; (1 - eps_T/2)^(t+1)
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const q_t_2 Real) ; (1 - eps_T_2/2)^t
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (>= eps_T 0.0) (<= eps_T eps_T_2) (<= eps_T_2 2.0))) ; [domain] 0 <= eps_T <= eps_T_2 <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (and (= q (- 1.0 (/ eps_T 2.0))) (= q_2 (- 1.0 (/ eps_T_2 2.0))))) ; [definition: q, q_2]
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(assert (=> (and (>= q_2 0.0) (<= q_2 1.0)) (and (>= q_t_2 0.0) (<= q_t_2 1.0)))) ; [lemma: power_range]
(assert (<= q_t_2 q_t)) ; [step: power-monotone]
(assert (= q_next (* q q_t))) ; [lemma: power_range] q^(t+1)
(define-fun goal () Bool (and (<= (* 2.0 (- 1.0 q_t)) (* 2.0 (- 1.0 q_t_2)))
     (<= q_next q_t)
     (<= q_t_2 q_t)))
(assert (not goal))
(check-sat)
