; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-gap-non-negative.smt2
; proof: sec-4.1.3-taylor (claims: sec-4.1.3-taylor)
; step 02-gap-non-negative: each factor of the gap is >= 0 and the denominator > 0
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(define-fun goal () Bool (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma)))))
      (a!2 (* (- 1.0 gamma) (+ (- 1.0 gamma) (/ (* gamma eps_T) 2.0)))))
(let ((a!3 (/ (* a!1 (/ (* gamma eps_T) 2.0)) a!2)))
  (>= a!3 0.0))))
(assert (not goal))
(check-sat)
