; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-centring.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 03-centring: line 3: subtracting the midpoint k from V changes neither inner product difference, since P_s and P_hat_s have mass 1: <P_s, V - k1> = <P_s, V> - k
; lemmas: stochastic_mass, inner_bilinear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; <P_s, V>
(declare-const ac Real) ; <P_s, V - k 1>
(declare-const b Real) ; <P_hat_s, V>
(declare-const bc Real) ; <P_hat_s, V - k 1>
(declare-const c Real) ; <P_hat_s, V_hat>
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const k Real) ; the midpoint 1/(2(1-gamma))
(assert (= ac (- a k))) ; [lemma: inner_bilinear] <P_s, V - k 1> = <P_s, V> - k <P_s, 1>, and <P_s, 1> = 1
(assert (= bc (- b k))) ; [lemma: inner_bilinear] <P_hat_s, V - k 1> = <P_hat_s, V> - k
(define-fun goal () Bool (let ((a!1 (>= (- (+ (- a b) b) c) 0.0))
      (a!2 (- (- (+ (- a b) b) c)))
      (a!4 (>= (- (+ (- ac bc) b) c) 0.0))
      (a!5 (- (- (+ (- ac bc) b) c))))
(let ((a!3 (ite a!1 (- (+ (- a b) b) c) a!2))
      (a!6 (ite a!4 (- (+ (- ac bc) b) c) a!5)))
  (= (+ eps_R (* gamma a!3)) (+ eps_R (* gamma a!6))))))
(assert (not goal))
(check-sat)
