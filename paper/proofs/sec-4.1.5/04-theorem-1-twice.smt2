; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-theorem-1-twice.smt2
; proof: sec-4.1.5 (claims: sec-4.1.5)
; step 04-theorem-1-twice: Theorem 1 applied to pi* and to pi_hat* (Eq. 4.2-4.3 hold for every policy): each absolute gap is at most Eq. 4.11
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; Eq. 4.11
(declare-const Hp Real) ; V_hat^{pi_hat*}_s in M_hat
(declare-const Hs Real) ; V_hat^{pi*}_s in M_hat
(declare-const Vp Real) ; V^{pi_hat*}_s in M
(declare-const Vs Real) ; V^{pi*}_s in M
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= B (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [definition: Eq. 4.11 as printed]
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (<= (ite (>= (- Vs Hs) 0.0) (- Vs Hs) (- (- Vs Hs)))
      (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [proof: thm-1/11-both-directions] Theorem 1 for pi*
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (<= (ite (>= (- Hp Vp) 0.0) (- Hp Vp) (- (- Hp Vp)))
      (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [proof: thm-1/11-both-directions] Theorem 1 for pi_hat* (the pair in the other order)
(define-fun goal () Bool (let ((a!1 (+ (ite (>= (- Vs Hs) 0.0) (- Vs Hs) (- (- Vs Hs)))
              (ite (>= (- Hp Vp) 0.0) (- Hp Vp) (- (- Hp Vp))))))
  (<= a!1 (* 2.0 B))))
(assert (not goal))
(check-sat)
