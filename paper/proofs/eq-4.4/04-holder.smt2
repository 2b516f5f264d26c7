; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-holder.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 04-holder: line 4: Hölder on <P_s - P_hat_s, V - k1> and <P_hat_s, V - V_hat>
; lemmas: inner_bilinear, holder
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const ac Real) ; <P_s, V - k 1>
(declare-const b Real) ; <P_hat_s, V>
(declare-const bc Real) ; <P_hat_s, V - k 1>
(declare-const c Real) ; <P_hat_s, V_hat>
(declare-const cinf Real) ; ||V - k 1||_inf
(declare-const e Real) ; ||P_s - P_hat_s||_1
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount
(declare-const nph Real) ; ||P_hat_s||_1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (<= (- ac bc) (* e cinf))
     (<= (- (- ac bc)) (* e cinf))
     (>= e 0.0)
     (>= cinf 0.0))) ; [lemma: holder] <P_s - P_hat_s, V - k 1> = ac - bc
(assert (and (<= (- b c) (* nph D)) (<= (- (- b c)) (* nph D)) (>= nph 0.0) (>= D 0.0))) ; [lemma: holder] <P_hat_s, V - V_hat> = b - c
(define-fun goal () Bool (let ((a!1 (>= (- (+ (- ac bc) b) c) 0.0)) (a!2 (- (- (+ (- ac bc) b) c))))
(let ((a!3 (ite a!1 (- (+ (- ac bc) b) c) a!2)))
  (<= (+ eps_R (* gamma a!3)) (+ eps_R (* gamma e cinf) (* gamma nph D))))))
(assert (not goal))
(check-sat)
