; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 10-both-directions.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 10-both-directions: by symmetry of the premises (WLOG in the text) the bound holds for |V_{0,s0} - V_hat_{0,s0}|
; lemmas: symmetric_premises
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the printed closed form
(declare-const d Real) ; V_{0,s0} - V_hat_{0,s0}
(assert (<= d B)) ; [step: 09-chain]
(assert (<= (- d) B)) ; [lemma: symmetric_premises] step 09 for (M_hat, M)
(define-fun goal () Bool (<= (ite (>= d 0.0) d (- d)) B))
(assert (not goal))
(check-sat)
