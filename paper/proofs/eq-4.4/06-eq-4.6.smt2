; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-eq-4.6.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 06-eq-4.6: line 5 (Eq. 4.6 at s): ||P_s - P_hat_s||_1 <= eps_T, ||V - k1||_inf <= 1/(2(1-gamma)), ||P_hat_s||_1 = 1
; lemmas: stochastic_mass
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const cinf Real) ; ||V - k 1||_inf
(declare-const e Real) ; ||P_s - P_hat_s||_1
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const k Real) ; the midpoint 1/(2(1-gamma))
(declare-const nph Real) ; ||P_hat_s||_1
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(assert (= k (/ 1.0 (* 2.0 (- 1.0 gamma))))) ; [definition: the midpoint of [0, 1/(1-gamma)]]
(assert (and (>= e 0.0) (<= e eps_T))) ; [premise: Eq. 4.2]
(assert (<= cinf k)) ; [step: 05-centred-range]
(assert (= nph 1.0)) ; [lemma: stochastic_mass]
(assert (and (>= cinf 0.0) (>= D 0.0))) ; [domain] norms
(define-fun goal () Bool (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma))) (* gamma D))))
  (<= (+ eps_R (* gamma e cinf) (* gamma nph D)) a!1)))
(assert (not goal))
(check-sat)
