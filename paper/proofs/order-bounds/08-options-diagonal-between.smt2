; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-options-diagonal-between.smt2
; proof: order-bounds (claims: order-bounds)
; step 08-options-diagonal-between: with a nonzero diagonal the supremum (|S| in place of |S| - 1) is at least the zero-diagonal one and at most the printed bound with |S| + 1 states, which compare evaluates
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const n Real) ; number of abstract states |S|
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (per entry)
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (>= n 2.0)) ; [domain] |S| >= 2
(define-fun goal () Bool (let ((a!1 (<= (- gamma (* (- n 1.0) eps_T)) 0.0))
      (a!3 (ite (<= (- gamma (* n eps_T)) 0.0) 0.0 (- gamma (* n eps_T))))
      (a!6 (+ (- 1.0 gamma) (* (- (+ n 1.0) 1.0) eps_T))))
(let ((a!2 (ite a!1 0.0 (- gamma (* (- n 1.0) eps_T))))
      (a!4 (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) (- 1.0 a!3)))))
(let ((a!5 (<= (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) (- 1.0 a!2))) a!4))
      (a!7 (<= a!4 (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) a!6)))))
  (and a!5 a!7)))))
(assert (not goal))
(check-sat)
