; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 10-finite-termwise.smt2
; proof: order-bounds (claims: order-bounds)
; step 10-finite-termwise: termwise: r - (r - eps_R) q^t <= eps_R + eps_T r t/2 (Bernoulli, since 1 - q = eps_T/2)
; lemmas: power_range, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= S_tight S_classic)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const r_max Real) ; rewards lie in [0, r_max]
(declare-const t Real) ; step
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (>= t 0.0)) ; [domain] t >= 0
(assert (<= (- 1.0 q_t) (* t (- 1.0 q)))) ; [step: bernoulli-step]
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(define-fun goal () Bool (<= (- r_max (* (- r_max eps_R) q_t)) (+ eps_R (/ (* eps_T r_max t) 2.0))))
(assert (not goal))
(check-sat)
