; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-finite-one-state.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 08-finite-one-state: over H undiscounted steps with one state the gap is H |R - R_hat| <= eps_R H (the sharp_finite value), attained by R = 1, R_hat = 1 - eps_R
; lemmas: bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const H Real) ; horizon
(declare-const V Real) ; V(s)
(declare-const W Real) ; V_hat(s)
(declare-const eps_R Real) ; reward error
(declare-const r Real) ; R(s)
(declare-const rh Real) ; R_hat(s)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0) (>= H 1.0))) ; [domain] 0 <= eps_R <= 1, H >= 1
(assert (and (= V (* H r)) (= W (* H rh)))) ; [lemma: bellman] V_0 = sum_{t<H} R
(assert (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)) ; [premise: Eq. 4.3]
(define-fun goal () Bool (let ((a!1 (<= (ite (>= (- V W) 0.0) (- V W) (- (- V W))) (* eps_R H)))
      (a!2 (=> (and (= r 1.0) (= rh (- 1.0 eps_R))) (= (- V W) (* eps_R H)))))
  (and a!1 a!2)))
(assert (not goal))
(check-sat)
