; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-b31-witness.smt2
; proof: beyond-options (claims: beyond-options)
; step 02-b31-witness: for (|S|-1) eps_T <= gamma: max(0, b) = b, the sharp form is the printed bound, attained by the witness of B.3.1
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; option reward bound
(declare-const bp Real) ; max(0, gamma - k eps_T), k = |S| - 1 (or |S| with a diagonal)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; per-entry error (Eq. B.1)
(declare-const gamma Real) ; discount
(declare-const n Int) ; |S|
(declare-const u Real) ; V_hat_s of a witness
(declare-const v Real) ; V_s of a witness
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 2)) ; [domain] |S| >= 2
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= bp (ite (<= a!1 0.0) 0.0 a!1)))) ; [definition: zero diagonal: k = |S| - 1]
(assert (<= (* (to_real (- n 1)) eps_T) gamma)) ; [premise: regime]
(assert (let ((a!1 (+ (- 1.0 gamma) (* (to_real (- n 1)) eps_T))))
  (= (- v u) (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) a!1))))) ; [proof: sec-B.3.1/02-gap] B.3.1
(define-fun goal () Bool (= (- v u) (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp)))))
(assert (not goal))
(check-sat)
