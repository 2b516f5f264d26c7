; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-reward-ranges.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 04-reward-ranges: line 6 (termwise): ||R^{pi_t}||_inf <= 1 and ||R - R_hat||_inf <= eps_R
; lemmas: series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L2c L3)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const dinf Real) ; ||R^{pi_t} - R_hat^{pi_t}||_inf
(declare-const eps_R Real) ; sup reward error at every step
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const rinf Real) ; ||R^{pi_t}||_inf
(assert (and (>= rinf 0.0) (<= rinf 1.0))) ; [premise: App. B.2] rewards in [0, 1]
(assert (<= dinf eps_R)) ; [premise: Eq. 4.3 at every step]
(assert (and (>= nPM 0.0) (>= nM 0.0))) ; [domain] norms
(define-fun goal () Bool (<= (+ (* nPM rinf) (* nM dinf)) (+ nPM (* nM eps_R))))
(assert (not goal))
(check-sat)
