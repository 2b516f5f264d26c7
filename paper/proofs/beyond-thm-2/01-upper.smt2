; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-upper.smt2
; proof: beyond-thm-2 (claims: beyond-thm-2)
; step 01-upper: |V - V_hat| <= Eq. 4.13 (Theorem 2) and |V - V_hat| <= V_MAX (both values lie in [0, V_MAX]), so |V - V_hat| <= min(Eq. 4.13, V_MAX)
; lemmas: sup_norm
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real)
(declare-const V_MAX Real) ; value bound
(declare-const d Real) ; V_s - V_hat_s
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const v0 Real) ; V_s
(declare-const w0 Real) ; V_hat_s
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R V_MAX) (> V_MAX 0.0))) ; [domain] 0 <= eps_R <= V_MAX
(assert (= d (- v0 w0))) ; [definition: the gap]
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (<= D a!2)))) ; [proof: thm-2/10-solve] Theorem 2: D = ||V - V_hat||_inf <= Eq. 4.13
(assert (and (<= d D) (<= (- d) D))) ; [lemma: sup_norm] |V_s - V_hat_s| <= D
(assert (and (>= v0 0.0) (<= v0 V_MAX) (>= w0 0.0) (<= w0 V_MAX))) ; [premise: Theorem 2] values in [0, V_MAX]
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (<= (ite (>= d 0.0) d (- d)) (ite (<= a!2 V_MAX) a!2 V_MAX)))))
(assert (not goal))
(check-sat)
