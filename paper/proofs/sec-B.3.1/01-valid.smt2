; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-valid.smt2
; proof: sec-B.3.1 (claims: sec-B.3.1)
; step 01-valid: the estimated entries gamma/(|S|-1) - eps_T are >= 0 exactly when (|S| - 1) eps_T <= gamma; entries differ by eps_T; rewards stay in [0, R_MAX]; rows have mass at most gamma
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 2)) ; [domain] |S| >= 2
(define-fun goal () Bool (let ((a!1 (- (/ gamma (to_real (- n 1))) eps_T))
      (a!2 (<= (* (to_real (- n 1)) eps_T) gamma))
      (a!3 (* (to_real (- n 1)) (/ gamma (to_real (- n 1))))))
(let ((a!4 (<= (* (to_real (- n 1)) a!1) gamma)))
  (and (= (>= a!1 0.0) a!2)
       (>= (- R_MAX eps_R) 0.0)
       (<= (- R_MAX eps_R) R_MAX)
       (= a!3 gamma)
       (=> a!2 a!4)))))
(assert (not goal))
(check-sat)
