; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 09-both-directions.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 09-both-directions: the premises are symmetric, so the same bound holds for V_hat_{s0} - V_{s0}; taking the sup over s0 (Eq. 4.12 as a recursion in D)
; lemmas: symmetric_premises, sup_norm
; termwise: the goal holds for the generic term; lemma sup_norm gives the sums: (let ((a!1 (+ eps_R (* gamma (/ eps_T 2.0) V_MAX) (* gamma (- 1.0 (/ eps_T 2.0)) D)))) (<= D a!1))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D Real) ; ||V - V_hat||_inf
(declare-const V_MAX Real) ; bound on every value of M and M_hat
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(declare-const lhs Real) ; V_{s0} - V_hat_{s0}
(assert (let ((a!1 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= lhs a!1))) ; [step: 08-chain]
(assert (let ((a!1 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= (- lhs) a!1))) ; [lemma: symmetric_premises] step 08 for (M_hat, M)
(define-fun goal () Bool (let ((a!1 (+ eps_R
              (* gamma (/ eps_T 2.0) V_MAX)
              (* gamma (- 1.0 (/ eps_T 2.0)) D))))
  (<= (ite (>= lhs 0.0) lhs (- lhs)) a!1)))
(assert (not goal))
(check-sat)
