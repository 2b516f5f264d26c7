; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-solve.smt2
; proof: eq-4.4 (claims: eq-4.4, eq-4.6, sec-B.1)
; step 08-solve: line 6: x <= a + gamma x with gamma < 1 gives x <= a/(1-gamma): Eq. 4.4 as printed
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(assert (let ((a!1 (+ eps_R (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma))) (* gamma D))))
  (<= D a!1))) ; [step: 07-chain-at-s]
(define-fun goal () Bool (let ((a!1 (+ (/ eps_R (- 1.0 gamma))
              (/ (* gamma eps_T) (* 2.0 (- 1.0 gamma) (- 1.0 gamma))))))
  (<= D a!1)))
(assert (not goal))
(check-sat)
