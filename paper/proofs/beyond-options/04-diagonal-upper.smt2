; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-diagonal-upper.smt2
; proof: beyond-options (claims: beyond-options)
; step 04-diagonal-upper: with a nonzero diagonal the s' = s term no longer vanishes: |P_{s,s_x} - P_hat_{s,s_x}| <= |S| eps_T, overlap >= gamma - |S| eps_T, and the same chain gives R/(1-gamma) - (R - eps_R)/(1 - max(0, gamma - |S| eps_T))
; lemmas: sum_of_bounded
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; option reward bound
(declare-const bp Real) ; max(0, gamma - k eps_T), k = |S| - 1 (or |S| with a diagonal)
(declare-const d Real) ; V_s - V_hat_s
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; per-entry error (Eq. B.1)
(declare-const gamma Real) ; discount
(declare-const n Int) ; |S|
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 2)) ; [domain] |S| >= 2
(assert (let ((a!1 (<= (- gamma (* (to_real n) eps_T)) 0.0)))
(let ((a!2 (ite a!1 0.0 (- gamma (* (to_real n) eps_T)))))
  (= bp a!2)))) ; [definition: with a diagonal: k = |S|]
(assert (<= (ite (>= d 0.0) d (- d))
    (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp))))) ; [lemma: sum_of_bounded] sec-B.3's chain with |S| terms in steps 02-05
(define-fun goal () Bool (<= (ite (>= d 0.0) d (- d))
    (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp)))))
(assert (not goal))
(check-sat)
