; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-tight-below-classic.smt2
; proof: sec-4.1.3-taylor (claims: sec-4.1.3-taylor)
; step 03-tight-below-classic: so Eq. 4.11 <= Eq. 4.4 for every gamma, eps_T, eps_R
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(assert (let ((a!1 (/ (* gamma eps_T) (* (* 2.0 (- 1.0 gamma)) (- 1.0 gamma))))
      (a!2 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0)))))
      (a!4 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma)))))
      (a!5 (* (- 1.0 gamma) (+ (- 1.0 gamma) (/ (* gamma eps_T) 2.0)))))
(let ((a!3 (- (+ (/ eps_R (- 1.0 gamma)) a!1)
              (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!2))))
      (a!6 (/ (* a!4 (/ (* gamma eps_T) 2.0)) a!5)))
  (= a!3 a!6)))) ; [step: 01-factored-gap]
(assert (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma)))))
      (a!2 (* (- 1.0 gamma) (+ (- 1.0 gamma) (/ (* gamma eps_T) 2.0)))))
(let ((a!3 (/ (* a!1 (/ (* gamma eps_T) 2.0)) a!2)))
  (>= a!3 0.0)))) ; [step: 02-gap-non-negative]
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0)))))
      (a!2 (+ (/ eps_R (- 1.0 gamma))
              (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma) (- 1.0 gamma))))))
  (<= (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1)) a!2)))
(assert (not goal))
(check-sat)
