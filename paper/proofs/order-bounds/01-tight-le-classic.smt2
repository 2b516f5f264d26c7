; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-tight-le-classic.smt2
; proof: order-bounds (claims: order-bounds)
; step 01-tight-le-classic: Eq. 4.11 <= Eq. 4.4, rewards in [0, r_max]
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= the reward range
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0)))))
      (a!2 (+ (/ eps_R (- 1.0 gamma))
              (/ (* gamma eps_T r_max) (* 2.0 (- 1.0 gamma) (- 1.0 gamma))))))
  (<= (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) a!1)) a!2)))
(assert (not goal))
(check-sat)
