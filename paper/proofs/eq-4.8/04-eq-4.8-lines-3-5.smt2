; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-eq-4.8-lines-3-5.smt2
; proof: eq-4.8 (claims: eq-4.8)
; step 04-eq-4.8-lines-3-5: lines 3-5: Eq. 4.7 for both vectors, unit masses, so ||p_bar||_1 = 1 - ||p - p_hat||_1/2
; lemmas: overlap_split, stochastic_mass
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const nbar Real) ; ||p_bar||_1
(declare-const nd Real) ; ||p - p_hat||_1
(declare-const np Real) ; ||p||_1
(declare-const nph Real) ; ||p_hat||_1
(declare-const nphm Real) ; ||p_hat - p_bar||_1
(declare-const npm Real) ; ||p - p_bar||_1
(declare-const npos Real) ; ||[p - p_bar]^+||_1
(assert (= npm (- np nbar))) ; [step: 01-eq-4.7]
(assert (= nd (+ npos nphm))) ; [step: 02-eq-4.8-line-1]
(assert (= npos npm)) ; [step: 03-eq-4.8-line-2]
(assert (= nphm (- nph nbar))) ; [lemma: overlap_split] Eq. 4.7 for p_hat
(assert (= np 1.0)) ; [lemma: stochastic_mass]
(assert (= nph 1.0)) ; [lemma: stochastic_mass]
(define-fun goal () Bool (= nbar (- 1.0 (/ nd 2.0))))
(assert (not goal))
(check-sat)
