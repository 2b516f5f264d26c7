; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 13-printed-bound.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 13-printed-bound: so |V_s - V_hat_s| is at most the printed bound
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the sharp form
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const b Real) ; gamma - (|S| - 1) eps_T
(declare-const bp Real) ; max(0, gamma - (|S| - 1) eps_T)
(declare-const d Real) ; V_s - V_hat_s
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 1)) ; [domain] |S| >= 1
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
(let ((a!2 (/ (- R_MAX eps_R) (- 1.0 (ite (>= a!1 0.0) a!1 0.0)))))
  (<= (ite (>= d 0.0) d (- d)) (- (/ R_MAX (- 1.0 gamma)) a!2))))) ; [step: 12-sharp-chain]
(assert (let ((a!1 (+ (- 1.0 gamma) (* (to_real (- n 1)) eps_T))))
  (<= B (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) a!1))))) ; [step: 11-below-printed]
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= b a!1))) ; [definition: b]
(assert (= bp (ite (>= b 0.0) b 0.0))) ; [definition: max(0, b)]
(assert (= B (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) (- 1.0 bp))))) ; [definition: the sharp form]
(define-fun goal () Bool (let ((a!1 (+ (- 1.0 gamma) (* (to_real (- n 1)) eps_T))))
  (<= (ite (>= d 0.0) d (- d))
      (- (/ R_MAX (- 1.0 gamma)) (/ (- R_MAX eps_R) a!1)))))
(assert (not goal))
(check-sat)
