; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-remark-reduces-to-eq-4.11.smt2
; proof: thm-2-monotone (claims: thm-2-monotone, sec-4.2-remark)
; step 06-remark-reduces-to-eq-4.11: the sentence after Theorem 2: with V_MAX = 1/(1-gamma), Eq. 4.13 equals Eq. 4.11 (Theorem 1)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(define-fun goal () Bool (let ((a!1 (+ eps_R (* gamma (/ eps_T 2.0) (/ 1.0 (- 1.0 gamma)))))
      (a!2 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= (/ a!1 a!2) (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!2)))))
(assert (not goal))
(check-sat)
