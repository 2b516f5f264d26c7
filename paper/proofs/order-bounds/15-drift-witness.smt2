; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 15-drift-witness.smt2
; proof: order-bounds (claims: order-bounds)
; step 15-drift-witness: the drift witness (s0 keeps its mass in M; M_hat leaks eps_T/2 of it per step into an absorbing state): P_hat^t_{s0}(s0) = q^t by induction, so ||P^t_{s0} - P_hat^t_{s0}||_1 = 2(1 - q^t) and the overlap is q^t
; lemmas: chapman_kolmogorov, power_range, induction
; termwise: the goal holds for the generic term; lemma induction gives the sums: (= a_t q_t)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a_next Real) ; P_hat^{t+1}_{s0}(s0)
(declare-const a_t Real) ; P_hat^t_{s0}(s0): the mass still at s0 in the estimate
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_next Real) ; (1 - eps_T/2)^(t+1)
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const r_max Real) ; rewards lie in [0, r_max]
(declare-const t Real) ; step
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (>= t 0.0)) ; [domain] t >= 0
(assert (= a_t q_t)) ; [premise: induction hypothesis]
(assert (= a_next (* q a_t))) ; [lemma: chapman_kolmogorov] only s0 feeds s0
(assert (= q_next (* q q_t))) ; [lemma: power_range] q^(t+1)
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(define-fun goal () Bool (and (= a_next q_next)
     (= (+ (- 1.0 a_t) (- 1.0 a_t)) (* 2.0 (- 1.0 q_t)))
     (= (ite (>= a_t 1.0) 1.0 a_t) q_t)))
(assert (not goal))
(check-sat)
