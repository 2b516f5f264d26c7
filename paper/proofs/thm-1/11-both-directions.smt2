; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 11-both-directions.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 11-both-directions: without loss of generality (the premises are symmetric in M and M_hat and Eq. 4.11 depends only on gamma, eps_T, eps_R): the chain for the swapped pair gives V_hat - V <= Eq. 4.11, so |V - V_hat| <= Eq. 4.11
; lemmas: symmetric_premises
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the right side of Eq. 4.11
(declare-const d Real) ; V^pi_{s0} - V_hat^pi_{s0}
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(assert (<= d B)) ; [step: 10-chain] for (M, M_hat)
(assert (<= (- d) B)) ; [lemma: symmetric_premises] step 10 for (M_hat, M)
(assert (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (= B (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1))))) ; [definition: Eq. 4.11 as printed]
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (<= (ite (>= d 0.0) d (- d)) (- (/ 1.0 (- 1.0 gamma)) (/ (- 1.0 eps_R) a!1)))))
(assert (not goal))
(check-sat)
