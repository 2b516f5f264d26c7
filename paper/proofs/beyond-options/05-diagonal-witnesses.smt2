; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-diagonal-witnesses.smt2
; proof: beyond-options (claims: beyond-options)
; step 05-diagonal-witnesses: with a diagonal, true options spread gamma/|S| over all |S| states (themselves included); estimates use gamma/|S| - eps_T when |S| eps_T <= gamma and never move otherwise; both gaps are the sharp form
; lemmas: bellman_unique, bellman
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
(assert (let ((a!1 (<= (- gamma (* (to_real n) eps_T)) 0.0)))
(let ((a!2 (ite a!1 0.0 (- gamma (* (to_real n) eps_T)))))
  (= bp a!2)))) ; [definition: with a diagonal: k = |S|]
(assert (let ((a!1 (/ (- R_MAX eps_R) (+ (- 1.0 gamma) (* (to_real n) eps_T)))))
(let ((a!2 (ite (<= (* (to_real n) eps_T) gamma) a!1 (- R_MAX eps_R))))
  (and (= v (+ R_MAX (* gamma v))) (= u a!2))))) ; [lemma: bellman] constant solutions of both Bellman systems
(define-fun goal () Bool (let ((a!1 (= (- v u)
              (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp)))))
      (a!2 (>= (- (/ gamma (to_real n)) eps_T) 0.0))
      (a!4 (=> (>= (* (to_real n) eps_T) gamma)
               (<= (/ gamma (to_real n)) eps_T))))
(let ((a!3 (=> (<= (* (to_real n) eps_T) gamma) a!2)))
  (and a!1 a!3 a!4))))
(assert (not goal))
(check-sat)
