; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-never-above.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 05-never-above: and never above Eq. 4.11
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (<= (/ eps_R (- 1.0 gamma)) (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1)))))
(assert (not goal))
(check-sat)
