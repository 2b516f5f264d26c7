; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-chain-at-s.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 07-chain-at-s: lines 1-5 together: |V_s - V_hat_s| <= eps_R + gamma eps_T / (2(1-gamma)) + gamma ||V - V_hat||_inf (Eq. 4.6)
; lemmas: sup_norm
; termwise: the goal holds for the generic term; lemma sup_norm gives the sums: (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma))) (* gamma D)))) (<= D a!1))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const V Real) ; V^pi_s
(declare-const Vh Real) ; V_hat^pi_s
(declare-const a Real) ; <P_s, V>
(declare-const ac Real) ; <P_s, V - k 1>
(declare-const b Real) ; <P_hat_s, V>
(declare-const bc Real) ; <P_hat_s, V - k 1>
(declare-const c Real) ; <P_hat_s, V_hat>
(declare-const cinf Real) ; ||V - k 1||_inf
(declare-const e Real) ; ||P_s - P_hat_s||_1
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const lhs Real) ; |V_s - V_hat_s|
(declare-const nph Real) ; ||P_hat_s||_1
(declare-const r Real) ; R^pi_s
(declare-const rh Real) ; R_hat^pi_s
(assert (= lhs (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh))))) ; [definition: |V_s - V_hat_s|]
(assert (let ((a!1 (- (- (+ r (* gamma a)) rh) (* gamma c))))
  (= (ite (>= (- V Vh) 0.0) (- V Vh) (- (- V Vh)))
     (ite (>= a!1 0.0) a!1 (- a!1))))) ; [step: 01-bellman]
(assert (let ((a!1 (- (- (+ r (* gamma a)) rh) (* gamma c)))
      (a!2 (>= (- (+ (- a b) b) c) 0.0))
      (a!3 (- (- (+ (- a b) b) c))))
(let ((a!4 (ite a!2 (- (+ (- a b) b) c) a!3)))
  (<= (ite (>= a!1 0.0) a!1 (- a!1)) (+ eps_R (* gamma a!4)))))) ; [step: 02-triangle-and-reward]
(assert (let ((a!1 (>= (- (+ (- a b) b) c) 0.0))
      (a!2 (- (- (+ (- a b) b) c)))
      (a!4 (>= (- (+ (- ac bc) b) c) 0.0))
      (a!5 (- (- (+ (- ac bc) b) c))))
(let ((a!3 (ite a!1 (- (+ (- a b) b) c) a!2))
      (a!6 (ite a!4 (- (+ (- ac bc) b) c) a!5)))
  (= (+ eps_R (* gamma a!3)) (+ eps_R (* gamma a!6)))))) ; [step: 03-centring]
(assert (let ((a!1 (>= (- (+ (- ac bc) b) c) 0.0)) (a!2 (- (- (+ (- ac bc) b) c))))
(let ((a!3 (ite a!1 (- (+ (- ac bc) b) c) a!2)))
  (<= (+ eps_R (* gamma a!3)) (+ eps_R (* gamma e cinf) (* gamma nph D)))))) ; [step: 04-holder]
(assert (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma))) (* gamma D))))
  (<= (+ eps_R (* gamma e cinf) (* gamma nph D)) a!1))) ; [step: 06-eq-4.6]
(define-fun goal () Bool (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma))) (* gamma D))))
  (<= lhs a!1)))
(assert (not goal))
(check-sat)
