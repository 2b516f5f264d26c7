; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 options_tight-gamma.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step options_tight-gamma: options_tight is non-decreasing in gamma
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const gamma_2 Real) ; a second gamma
(declare-const n Real) ; number of abstract states |S|
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (per entry)
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (>= n 2.0)) ; [domain] |S| >= 2
(assert (and (> gamma_2 0.0) (< gamma_2 1.0))) ; [domain] 0 < gamma < 1 (for gamma_2)
(assert (and (>= eps_T 0.0) (<= eps_T gamma_2))) ; [domain] 0 <= eps_T <= gamma (per entry) (for gamma_2)
(assert (<= gamma gamma_2)) ; [domain] gamma <= gamma_2
(define-fun goal () Bool (let ((a!1 (/ (- r_max eps_R) (+ (- 1.0 gamma) (* (- n 1.0) eps_T))))
      (a!2 (/ (- r_max eps_R) (+ (- 1.0 gamma_2) (* (- n 1.0) eps_T)))))
  (<= (- (/ r_max (- 1.0 gamma)) a!1) (- (/ r_max (- 1.0 gamma_2)) a!2))))
(assert (not goal))
(check-sat)
