; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-witness-optimal-policies.smt2
; proof: beyond-sec-4.1.5 (claims: beyond-sec-4.1.5)
; step 03-witness-optimal-policies: a is optimal in M (its value is V_MAX) and b is optimal in M_hat (V_hat_b >= V_hat_a)
; lemmas: bellman_unique, optimal_policy, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const c Real) ; the reward of b in M
(declare-const e Real) ; eps_T/2
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const r_max Real) ; reward bound
(declare-const va Real) ; V(s0) under action a in M
(declare-const vb Real) ; V(s0) under b in M
(declare-const wa Real) ; V_hat(s0) under a
(declare-const wb Real) ; V_hat(s0) under b
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (= e (/ eps_T 2.0))) ; [definition: e]
(assert (let ((a!1 (- (- r_max (* 2.0 eps_R)) (/ (* gamma e r_max) (- 1.0 gamma)))))
  (= c (ite (<= a!1 0.0) 0.0 a!1)))) ; [definition: c = max(0, r - 2 eps_R - gamma e r/(1-gamma))]
(assert (let ((a!1 (= vb (+ c (* gamma (- 1.0 e) vb)))))
  (and (= va (+ r_max (* gamma va))) a!1))) ; [lemma: bellman] M at s0: a stays and earns r; b earns c and falls to z (value 0) w.p. e
(assert (let ((a!1 (= wa (+ (- r_max eps_R) (* gamma (- 1.0 e) wa))))
      (a!2 (+ (* (- 1.0 e) wb) (* e (/ r_max (- 1.0 gamma))))))
  (and a!1 (= wb (+ c eps_R (* gamma a!2)))))) ; [lemma: bellman] M_hat at s0: a earns r - eps_R and falls to z w.p. e; b earns c + eps_R and jumps to h (value r/(1-gamma)) w.p. e
(define-fun goal () Bool (and (= va (/ r_max (- 1.0 gamma))) (>= va vb) (>= wb wa)))
(assert (not goal))
(check-sat)
