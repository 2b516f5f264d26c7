; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-chain.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 08-chain: lines 1-9: V_{s0} - V_hat_{s0} <= eps_R + gamma (eps_T/2) V_MAX + gamma (1 - eps_T/2) ||V - V_hat||_inf
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const V0 Real) ; V^pi_{s0}
(declare-const V_MAX Real) ; bound on every value of M and M_hat
(declare-const W0 Real) ; V_hat^pi_{s0}
(declare-const a Real) ; <P_{s0}, V>
(declare-const b Real) ; <P_hat_{s0}, V_hat>
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const i1 Real) ; <P_{s0} - P_bar_{s0}, V>
(declare-const i2 Real) ; <P_hat_{s0} - P_bar_{s0}, V_hat>
(declare-const i3 Real) ; <P_bar_{s0}, V - V_hat>
(declare-const lhs Real) ; V_{s0} - V_hat_{s0}
(declare-const n1 Real) ; ||P_{s0} - P_bar_{s0}||_1
(declare-const o Real) ; ||P_bar_{s0}||_1
(declare-const r Real) ; R^pi_{s0}
(declare-const rh Real) ; R_hat^pi_{s0}
(declare-const vinf Real) ; ||V||_inf
(assert (= lhs (- V0 W0))) ; [definition: the gap at s0]
(assert (= (- V0 W0) (+ (- r rh) (* gamma (- a b))))) ; [step: 01-bellman]
(assert (let ((a!1 (+ (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) (* gamma (- a b)))))
  (<= (+ (- r rh) (* gamma (- a b))) a!1))) ; [step: 02-absolute-reward]
(assert (let ((a!1 (+ (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) (* gamma (- a b)))))
  (<= a!1 (+ eps_R (* gamma (- a b)))))) ; [step: 03-eps-r]
(assert (let ((a!1 (+ eps_R (* gamma (+ (- i1 i2) i3)))))
  (= (+ eps_R (* gamma (- a b))) a!1))) ; [step: 04-overlap-identity]
(assert (let ((a!1 (+ eps_R (* gamma (+ (- i1 i2) i3)))))
  (<= a!1 (+ eps_R (* gamma (+ i1 i3)))))) ; [step: 05-drop]
(assert (let ((a!1 (+ eps_R (* gamma (+ (* n1 vinf) (* o D))))))
  (<= (+ eps_R (* gamma (+ i1 i3))) a!1))) ; [step: 06-holder]
(assert (let ((a!1 (+ eps_R (* gamma (+ (* n1 vinf) (* o D)))))
      (a!2 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= a!1 a!2))) ; [step: 07-eq-4.12]
(define-fun goal () Bool (let ((a!1 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= lhs a!1)))
(assert (not goal))
(check-sat)
