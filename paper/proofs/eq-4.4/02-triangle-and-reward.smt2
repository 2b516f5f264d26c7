; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-triangle-and-reward.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 02-triangle-and-reward: line 2: the triangle inequality, |R_s - R_hat_s| <= eps_R, and adding and subtracting <P_hat_s, V>
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; <P_s, V>
(declare-const b Real) ; <P_hat_s, V>
(declare-const c Real) ; <P_hat_s, V_hat>
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const r Real) ; R^pi_s
(declare-const rh Real) ; R_hat^pi_s
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)) ; [premise: Eq. 4.3]
(define-fun goal () Bool (let ((a!1 (- (- (+ r (* gamma a)) rh) (* gamma c)))
      (a!2 (>= (- (+ (- a b) b) c) 0.0))
      (a!3 (- (- (+ (- a b) b) c))))
(let ((a!4 (ite a!2 (- (+ (- a b) b) c) a!3)))
  (<= (ite (>= a!1 0.0) a!1 (- a!1)) (+ eps_R (* gamma a!4))))))
(assert (not goal))
(check-sat)
