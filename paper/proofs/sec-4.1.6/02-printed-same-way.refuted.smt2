; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-printed-same-way.refuted.smt2
; proof: sec-4.1.6 (claims: sec-4.1.6)
; step 02-printed-same-way: as printed ('in much the same way'): Abel et al.'s bound is the linearisation of the options bound, as Eq. 4.4 is of Eq. 4.11
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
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
(assert (or (> eps_T 0.0) (> eps_R 0.0))) ; [premise: some error]
(define-fun goal () Bool (let ((a!1 (+ (/ eps_R (- 1.0 gamma))
              (/ (* (- n 1.0) eps_T R_MAX) (* (- 1.0 gamma) (- 1.0 gamma))))))
  (= (/ (+ eps_R (* n eps_T R_MAX)) (* (- 1.0 gamma) (- 1.0 gamma))) a!1)))
(assert (not goal))
(check-sat)
(get-model)
