; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-bellman.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 01-bellman: line 1: |V_s - V_hat_s| = |R_s + gamma <P_s, V> - R_hat_s - gamma <P_hat_s, V_hat>| (Eq. 4.5)
; lemmas: bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V^pi_s
(declare-const Vh Real) ; V_hat^pi_s
(declare-const a Real) ; <P_s, V>
(declare-const c Real) ; <P_hat_s, V_hat>
(declare-const gamma Real) ; discount
(declare-const r Real) ; R^pi_s
(declare-const rh Real) ; R_hat^pi_s
(assert (= V (+ r (* gamma a)))) ; [lemma: bellman]
(assert (= Vh (+ rh (* gamma c)))) ; [lemma: bellman]
(define-fun goal () Bool (let ((a!1 (- (- (+ r (* gamma a)) rh) (* gamma c))))
  (= (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh)))
     (ite (>= a!1 0.0) a!1 (- a!1)))))
(assert (not goal))
(check-sat)
