; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-upper.smt2
; proof: beyond-sec-4.1.5 (claims: beyond-sec-4.1.5)
; step 01-upper: the loss is at most 2 Eq. 4.11 (Sec. 4.1.5) and at most V_MAX (V* <= V_MAX, V^{pi_hat*} >= 0)
; lemmas: reward_scaling, value_range
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const Vp Real) ; V^{pi_hat*}(s)
(declare-const Vs Real) ; V*(s)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const loss Real) ; V*(s) - V^{pi_hat*}(s) in M
(declare-const r_max Real) ; reward bound
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (= loss (- Vs Vp))) ; [definition: the loss]
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 (/ eps_R r_max)) a!1))))
  (<= (- (/ Vs r_max) (/ Vp r_max)) (* 2.0 a!2))))) ; [proof: sec-4.1.5/05-chain] Sec. 4.1.5 for the rewards divided by r_max (in [0, 1], reward error eps_R/r_max)
(assert (and (>= Vs 0.0) (<= Vs (/ r_max (- 1.0 gamma))))) ; [lemma: value_range]
(assert (and (>= Vp 0.0) (<= Vp (/ r_max (- 1.0 gamma))))) ; [lemma: value_range]
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (* 2.0 (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) a!1)))))
(let ((a!3 (ite (<= a!2 (/ r_max (- 1.0 gamma))) a!2 (/ r_max (- 1.0 gamma)))))
  (<= loss a!3)))))
(assert (not goal))
(check-sat)
