; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 tight_finite-H.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step tight_finite-H: adding a step adds the term r - (r - eps_R) q^H >= 0
; lemmas: power_range
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const eps_T_2 Real)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_2 Real) ; 1 - eps_T_2/2
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const q_t_2 Real) ; (1 - eps_T_2/2)^t
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (>= eps_T 0.0) (<= eps_T eps_T_2) (<= eps_T_2 2.0))) ; [domain] 0 <= eps_T <= eps_T_2 <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (and (= q (- 1.0 (/ eps_T 2.0))) (= q_2 (- 1.0 (/ eps_T_2 2.0))))) ; [definition: q, q_2]
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(assert (=> (and (>= q_2 0.0) (<= q_2 1.0)) (and (>= q_t_2 0.0) (<= q_t_2 1.0)))) ; [lemma: power_range]
(define-fun goal () Bool (>= (- r_max (* (- r_max eps_R) q_t)) 0.0))
(assert (not goal))
(check-sat)
