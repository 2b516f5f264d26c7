; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-masses.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 02-masses: line 3 = line 4: ||(P + P_hat)^T||_1 = 2 and ||x + x_hat||_1 = 2 (every row and every distribution has mass 1)
; lemmas: stochastic_mass
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const n_diff Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const n_pm Real) ; ||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1
(declare-const n_pp Real) ; ||(P + P_hat)^T||_1 = max_s ||P_s + P_hat_s||_1
(declare-const n_sum Real) ; ||P^t_{s0} + P_hat^t_{s0}||_1
(assert (= (/ n_pp 2.0) 1.0)) ; [lemma: stochastic_mass] rows of P and P_hat have mass 1, so each row of P + P_hat has L1 norm 2
(assert (= (/ n_sum 2.0) 1.0)) ; [lemma: stochastic_mass] P^t_{s0} and P_hat^t_{s0} have mass 1
(assert (= n_diff d)) ; [definition: x - x_hat]
(define-fun goal () Bool (= (/ (+ (* n_diff n_pp) (* n_sum n_pm)) 2.0) (+ d n_pm)))
(assert (not goal))
(check-sat)
