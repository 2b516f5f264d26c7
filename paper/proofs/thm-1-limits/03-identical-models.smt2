; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-identical-models.smt2
; proof: thm-1-limits (claims: thm-1-limits)
; step 03-identical-models: at eps_R = eps_T = 0, Eq. 4.11 is 0
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(define-fun goal () Bool (let ((a!1 (- (/ 1.0 (- 1.0 gamma)) (/ 1.0 (- 1.0 (* gamma 1.0))))))
  (= a!1 0.0)))
(assert (not goal))
(check-sat)
