; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 10-chain.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 10-chain: both displays chained: V_{s0} - V_hat_{s0} <= Eq. 4.11
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the right side of Eq. 4.11
(declare-const L2 Real) ; the series on line 2 of the proof
(declare-const L3 Real) ; the series on line 3 of the proof
(declare-const L4 Real) ; the series on line 4 of the proof
(declare-const L5 Real) ; the series on line 5 of the proof
(declare-const L6 Real) ; the series on line 6 of the proof
(declare-const L7 Real) ; the series on line 7 of the proof
(declare-const L8 Real) ; the series on line 8 of the proof
(declare-const L9 Real) ; the series on line 9 of the proof
(declare-const d Real) ; V^pi_{s0} - V_hat^pi_{s0}
(assert (= d L2)) ; [step: 01-series]
(assert (= L2 L3)) ; [step: 02-add-and-subtract]
(assert (<= L3 L4)) ; [step: 03-drop-third-term]
(assert (<= L4 L5)) ; [step: 04-holder]
(assert (<= L5 L6)) ; [step: 05-reward-ranges]
(assert (= L6 L7)) ; [step: 06-split-eq-4.7]
(assert (= L7 L8)) ; [step: 07-unit-mass]
(assert (<= L8 L9)) ; [step: 08-eq-4.10]
(assert (= L9 B)) ; [step: 09-geometric-sums]
(define-fun goal () Bool (<= d B))
(assert (not goal))
(check-sat)
