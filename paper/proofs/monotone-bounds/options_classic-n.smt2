; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 options_classic-n.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step options_classic-n: options_classic is non-decreasing in n
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const n Real) ; number of abstract states |S|
(declare-const n_2 Real) ; a second n
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (per entry)
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= r_max
(assert (>= n 2.0)) ; [domain] |S| >= 2
(assert (>= n_2 2.0)) ; [domain] |S| >= 2 (for n_2)
(assert (<= n n_2)) ; [domain] n <= n_2
(define-fun goal () Bool (<= (/ (+ eps_R (* n eps_T r_max)) (* (- 1.0 gamma) (- 1.0 gamma)))
    (/ (+ eps_R (* n_2 eps_T r_max)) (* (- 1.0 gamma) (- 1.0 gamma)))))
(assert (not goal))
(check-sat)
