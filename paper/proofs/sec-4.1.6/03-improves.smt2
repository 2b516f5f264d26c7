; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-improves.smt2
; proof: sec-4.1.6 (claims: sec-4.1.6)
; step 03-improves: the options bound never exceeds Abel et al.'s
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; reward bound
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; per-entry error
(declare-const gamma Real) ; discount
(declare-const n Real) ; |S|
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 2.0)) ; [domain] |S| >= 2 (relaxed to a real)
(define-fun goal () Bool (let ((a!1 (/ (- R_MAX eps_R) (+ (- 1.0 gamma) (* (- n 1.0) eps_T)))))
  (<= (- (/ R_MAX (- 1.0 gamma)) a!1)
      (/ (+ eps_R (* n eps_T R_MAX)) (* (- 1.0 gamma) (- 1.0 gamma))))))
(assert (not goal))
(check-sat)
