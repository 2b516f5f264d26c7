; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 13-witness-gap.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 13-witness-gap: Sec. 4.1.4: solving both Bellman systems, V(s1) - V_hat(s1) equals Eq. 4.11 (the values are the unique solutions)
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the right side of Eq. 4.11
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const u1 Real) ; V_hat(s1)
(declare-const u2 Real) ; V_hat(s2)
(declare-const v1 Real) ; V(s1)
(declare-const v2 Real) ; V(s2)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(assert (and (= v1 (+ 1.0 (* gamma v1))) (= v2 (+ 0.0 (* gamma v2))))) ; [lemma: bellman] M: both states loop, R(s1) = 1, R(s2) = 0
(assert (let ((a!1 (+ (* (- 1.0 (/ eps_T 2.0)) u1) (* (/ eps_T 2.0) u2))))
  (and (= u1 (+ (- 1.0 eps_R) (* gamma a!1))) (= u2 (+ 0.0 (* gamma u2)))))) ; [lemma: bellman] M_hat: s1 pays 1 - eps_R and moves to s2 with probability eps_T/2
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= B (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [definition: Eq. 4.11 as printed]
(define-fun goal () Bool (= (- v1 u1) B))
(assert (not goal))
(check-sat)
