; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-factored-gap.smt2
; proof: sec-4.1.3-taylor (claims: sec-4.1.3-taylor)
; step 01-factored-gap: Eq. 4.4 - Eq. 4.11 = (eps_R + gamma eps_T/(2(1-gamma))) (gamma eps_T/2) / ((1-gamma)(1 - gamma + gamma eps_T/2))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(define-fun goal () Bool (let ((a!1 (/ (* gamma eps_T) (* (* 2.0 (- 1.0 gamma)) (- 1.0 gamma))))
      (a!2 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0)))))
      (a!4 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma)))))
      (a!5 (* (- 1.0 gamma) (+ (- 1.0 gamma) (/ (* gamma eps_T) 2.0)))))
(let ((a!3 (- (+ (/ eps_R (- 1.0 gamma)) a!1)
              (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!2))))
      (a!6 (/ (* a!4 (/ (* gamma eps_T) 2.0)) a!5)))
  (= a!3 a!6))))
(assert (not goal))
(check-sat)
