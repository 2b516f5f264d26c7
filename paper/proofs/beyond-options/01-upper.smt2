; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-upper.smt2
; proof: beyond-options (claims: beyond-options)
; step 01-upper: the chain of sec-B.3 (steps 08-10) bounds the gap by the sharp form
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
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= bp (ite (<= a!1 0.0) 0.0 a!1)))) ; [definition: zero diagonal: k = |S| - 1]
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
(let ((a!2 (/ (- R_MAX eps_R) (- 1.0 (ite (>= a!1 0.0) a!1 0.0)))))
  (<= (ite (>= d 0.0) d (- d)) (- (/ R_MAX (- 1.0 gamma)) a!2))))) ; [proof: sec-B.3/12-sharp-chain] steps 08-12
(define-fun goal () Bool (<= (ite (>= d 0.0) d (- d))
    (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp)))))
(assert (not goal))
(check-sat)
