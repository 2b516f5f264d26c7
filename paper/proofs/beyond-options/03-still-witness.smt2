; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-still-witness.smt2
; proof: beyond-options (claims: beyond-options)
; step 03-still-witness: for (|S|-1) eps_T >= gamma: true options as in B.3.1, estimates that never move; every entry differs by gamma/(|S|-1) <= eps_T, and the gap R/(1-gamma) - (R - eps_R) is the sharp form (max(0, b) = 0)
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
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= bp (ite (<= a!1 0.0) 0.0 a!1)))) ; [definition: zero diagonal: k = |S| - 1]
(assert (>= (* (to_real (- n 1)) eps_T) gamma)) ; [premise: regime]
(assert (and (= v (+ R_MAX (* gamma v))) (= u (- R_MAX eps_R)))) ; [lemma: bellman] true options spread gamma/(|S|-1) over the other states (row mass gamma, constant value); the estimated options never move (all entries 0), so V_hat = R_hat
(define-fun goal () Bool (let ((a!1 (<= (/ gamma (to_real (- n 1))) eps_T))
      (a!2 (= (- v u)
              (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp))))))
  (and a!1 a!2)))
(assert (not goal))
(check-sat)
