; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-gap.smt2
; proof: sec-B.3.1 (claims: sec-B.3.1)
; step 02-gap: the constant vectors solve both Bellman systems (unique solutions), and their difference is the printed bound
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(declare-const u Real) ; V_hat_s
(declare-const v Real) ; V_s (the same at every s, by symmetry)
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 2)) ; [domain] |S| >= 2
(assert (let ((a!1 (* (to_real (- n 1)) (/ gamma (to_real (- n 1))) v)))
  (= v (+ R_MAX a!1)))) ; [lemma: bellman] each true option spreads gamma over the |S| - 1 other states
(assert (let ((a!1 (- (/ gamma (to_real (- n 1))) eps_T)))
(let ((a!2 (+ (- R_MAX eps_R) (* (to_real (- n 1)) a!1 u))))
  (= u a!2)))) ; [lemma: bellman] each estimate spreads gamma - (|S| - 1) eps_T
(define-fun goal () Bool (let ((a!1 (+ (- 1.0 gamma) (* (to_real (- n 1)) eps_T))))
  (= (- v u) (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) a!1)))))
(assert (not goal))
(check-sat)
