; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-eq-4.10.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 06-eq-4.10: line 8 (termwise): ||M^t||_1 >= (1 - eps_T/2)^t; Eq. 4.10's proof uses only the overlap of each step's row pair, so it holds for time-dependent chains
; lemmas: series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L4 L5)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const q_t Real) ; (1 - eps_T/2)^t
(assert (>= H 1.0)) ; [domain] H >= 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (>= nM q_t)) ; [proof: eq-4.10/11-induction] Eq. 4.10 with P^{pi_t}
(define-fun goal () Bool (<= (+ (- 1.0 nM) (* nM eps_R)) (+ 1.0 (* (- eps_R 1.0) q_t))))
(assert (not goal))
(check-sat)
