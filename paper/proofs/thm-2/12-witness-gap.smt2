; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 12-witness-gap.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 12-witness-gap: Sec. 4.2.1: the gap at s1 equals Eq. 4.13
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V_MAX Real) ; bound on every value of M and M_hat
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const u1 Real) ; V_hat(s1)
(declare-const u2 Real) ; V_hat(s2)
(declare-const v1 Real) ; V(s1)
(declare-const v2 Real) ; V(s2)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(assert (> V_MAX 0.0)) ; [domain] V_MAX > 0
(assert (let ((a!1 (= v1 (+ (* (- 1.0 gamma) V_MAX) (* gamma v1)))))
  (and a!1 (= v2 (* gamma v2))))) ; [lemma: bellman] M: both states loop; R(s1) = (1-gamma) V_MAX, R(s2) = 0
(assert (let ((a!1 (+ (* (- 1.0 (/ eps_T 2.0)) u1) (* (/ eps_T 2.0) u2))))
(let ((a!2 (+ (- (* (- 1.0 gamma) V_MAX) eps_R) (* gamma a!1))))
  (and (= u1 a!2) (= u2 (* gamma u2)))))) ; [lemma: bellman] M_hat: R_hat(s1) = (1-gamma) V_MAX - eps_R, leak eps_T/2 to s2
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (= (- v1 u1) a!2))))
(assert (not goal))
(check-sat)
