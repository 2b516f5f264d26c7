; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-overlap-route.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 06-overlap-route: the overlap route: ||P^t - P_hat^t||_1 = 2 (1 - ||M^t||_1) (Eq. 4.8 for the t-step distributions) <= 2 (1 - (1 - eps_T/2)^t) (Eq. 4.10), which is at most min(2, t eps_T) (Bernoulli)
; lemmas: overlap_identity, power_range
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const m Real) ; ||M^t_{s0}||_1
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const t Real) ; the step t >= 0
(assert (and (= (* 2.0 m) (- 2.0 d)) (>= m 0.0) (>= d 0.0))) ; [lemma: overlap_identity] t-step distributions have mass 1
(assert (>= m q_t)) ; [proof: eq-4.10/11-induction] Eq. 4.10
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (=> (and (>= q 0.0) (<= q 1.0)) (and (>= q_t 0.0) (<= q_t 1.0)))) ; [lemma: power_range]
(assert (<= (- 1.0 q_t) (* t (- 1.0 q)))) ; [proof: order-bounds/bernoulli-step] 1 - q^t <= t (1 - q)
(assert (and (>= eps_T 0.0) (<= eps_T 2.0) (>= t 0.0))) ; [domain] 0 <= eps_T <= 2, t >= 0
(define-fun goal () Bool (and (<= d (* 2.0 (- 1.0 q_t)))
     (<= (* 2.0 (- 1.0 q_t)) 2.0)
     (<= (* 2.0 (- 1.0 q_t)) (* t eps_T))))
(assert (not goal))
(check-sat)
