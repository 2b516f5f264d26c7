; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-eps-r-one.smt2
; proof: thm-1-limits (claims: thm-1-limits)
; step 02-eps-r-one: at eps_R = 1, Eq. 4.11 equals 1/(1-gamma) = V_MAX for every eps_T
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= (- (/ 1.0 (- 1.0 gamma)) (/ 0.0 a!1)) (/ 1.0 (- 1.0 gamma)))))
(assert (not goal))
(check-sat)
