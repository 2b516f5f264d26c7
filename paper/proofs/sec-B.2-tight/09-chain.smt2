; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 09-chain.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 09-chain: lines 1-9: V_{0,s0} - V_hat_{0,s0} <= the printed bound (eps_T > 0)
; lemmas: bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the printed closed form
(declare-const L1 Real) ; sum on line 2
(declare-const L2 Real) ; sum on line 3
(declare-const L2b Real) ; sum on line 4
(declare-const L2c Real) ; sum on line 5
(declare-const L3 Real) ; sum on line 6
(declare-const L4 Real) ; sum on line 7
(declare-const L5 Real) ; sum on line 8
(declare-const d Real) ; V_{0,s0} - V_hat_{0,s0}
(assert (= L1 L2)) ; [step: 01-series]
(assert (<= L2 L2b)) ; [step: 02-drop-third-term]
(assert (<= L2b L2c)) ; [step: 03-holder]
(assert (<= L2c L3)) ; [step: 04-reward-ranges]
(assert (= L3 L4)) ; [step: 05-split]
(assert (<= L4 L5)) ; [step: 06-eq-4.10]
(assert (= L5 B)) ; [step: 07-closed-form]
(assert (= d L1)) ; [lemma: bellman] the value as a finite sum
(define-fun goal () Bool (<= d B))
(assert (not goal))
(check-sat)
