; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-sec-4.2.1-witness.smt2
; proof: beyond-thm-2 (claims: beyond-thm-2)
; step 03-sec-4.2.1-witness: for eps_R <= (1-gamma) V_MAX the witness of Sec. 4.2.1 is valid and its gap is Eq. 4.13 = min(Eq. 4.13, V_MAX)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V_MAX Real) ; value bound
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const v0 Real) ; V_s
(declare-const w0 Real) ; V_hat_s
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R V_MAX) (> V_MAX 0.0))) ; [domain] 0 <= eps_R <= V_MAX
(assert (<= eps_R (* (- 1.0 gamma) V_MAX))) ; [premise: regime]
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (= (<= a!2 V_MAX) (<= eps_R (* (- 1.0 gamma) V_MAX)))))) ; [proof: thm-2-monotone/02-below-vmax-iff] Eq. 4.13 <= V_MAX iff eps_R <= (1-gamma) V_MAX
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (= (- v0 w0) a!2)))) ; [proof: thm-2/12-witness-gap] the Sec. 4.2.1 witness (valid in this regime, step 11) attains Eq. 4.13
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (= (- v0 w0) (ite (<= a!2 V_MAX) a!2 V_MAX)))))
(assert (not goal))
(check-sat)
