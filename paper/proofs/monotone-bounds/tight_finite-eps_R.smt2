; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 tight_finite-eps_R.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step tight_finite-eps_R: each term is non-decreasing in eps_R
; lemmas: power_range, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= TF TF_2)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_R_2 Real) ; a second eps_R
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
(assert (and (<= eps_R eps_R_2) (<= eps_R_2 r_max))) ; [domain] eps_R <= eps_R_2 <= r_max
(define-fun goal () Bool (<= (- r_max (* (- r_max eps_R) q_t)) (- r_max (* (- r_max eps_R_2) q_t))))
(assert (not goal))
(check-sat)
